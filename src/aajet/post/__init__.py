"""aajet.post layer (see DESIGN.md, Layers)."""
