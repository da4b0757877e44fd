# Hierarchical spatial hash and references (thesis ch. 5): uses only core.
tomato_module(tomato_spatial DEPS tomato_core)
