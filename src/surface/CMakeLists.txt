# Fluid surface extraction (thesis ch. 7): uses spatial; membranes as triangle views.
tomato_module(tomato_surface DEPS tomato_spatial)
