"""aajet.io layer (see DESIGN.md, Layers)."""
