"""Episodes recorded and drawn (render.py): the render command's frames and training's end-of-run video."""
