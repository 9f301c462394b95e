"""aajet.theory layer (see DESIGN.md, Layers)."""
