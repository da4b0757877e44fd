# Contact between particles/vertices and membranes (thesis ch. 6).
tomato_module(tomato_contact DEPS tomato_cloth tomato_fluid tomato_spatial)
