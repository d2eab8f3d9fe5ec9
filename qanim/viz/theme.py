"""The book's colours, shared by the pyvista scenes and the matplotlib figures."""

AXIS_COLORS = ("#d62728", "#2ca02c", "#1f77b4")  # x, y, z: red, green, blue
PLANE_COLORS = {
    "fuselage": "#d9d9d9",
    "left wing": "#ff7f0e",  # +y, orange
    "right wing": "#4c72b0",  # −y, blue
    "fin": "#e6b800",  # +z, gold
}
BACKGROUND = ("#ffffff", "#dde3ea")  # top and bottom of the 3D views' gradient
