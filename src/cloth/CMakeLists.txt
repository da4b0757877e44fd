# Mass-spring cloth (thesis ch. 4, 9.2): uses only core (+ CHOLMOD for implicit solves).
tomato_module(tomato_cloth DEPS tomato_core Tomato::Cholmod)
