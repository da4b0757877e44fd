# SPH fluids (thesis 9.1): uses spatial.
tomato_module(tomato_fluid DEPS tomato_spatial)
