"""aajet.mesh layer (see DESIGN.md, Layers)."""
