"""The control nodes: adapters of the core classes (convert messages, bind parameters, call the core)."""
