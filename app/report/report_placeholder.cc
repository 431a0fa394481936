// Replaced by the VTK renderer.
