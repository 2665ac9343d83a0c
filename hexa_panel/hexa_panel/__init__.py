"""hexa_panel: the operator panel in the browser (the ``hexa_panel`` node, :mod:`hexa_panel.panel_node`)."""
