"""aajet.gas layer (see DESIGN.md, Layers)."""
