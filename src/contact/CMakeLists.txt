# Contact between particles/vertices and membranes (thesis ch. 6); libpng reads the
# surface maps (sec. 6.4).
find_package(PNG REQUIRED)
tomato_module(tomato_contact DEPS tomato_cloth tomato_fluid tomato_spatial PNG::PNG)
