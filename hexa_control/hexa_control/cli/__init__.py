"""``hexa`` sub-commands of hexa_control (registered through the ``hexa.commands`` entry points)."""
