"""Serial bridge to the Arminno board: its protocol, the host link, the board's firmware logic and emulator."""
