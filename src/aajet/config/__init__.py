"""aajet.config layer (see DESIGN.md, Layers)."""
