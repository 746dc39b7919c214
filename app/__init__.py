"""The user-facing layer of shapemorph: the command line and the PySide6 GUI."""
