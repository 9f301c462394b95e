"""aajet.dem layer (see DESIGN.md, Layers)."""
