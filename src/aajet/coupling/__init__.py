"""aajet.coupling layer (see DESIGN.md, Layers)."""
