# Mass-spring cloth (thesis ch. 4, 9.2): uses only core (+ CHOLMOD for implicit solves).
tomato_module(tomato_cloth DEPS tomato_core Tomato::Cholmod)
# sqrt without errno: the hot spring loops then need no branch per sqrt (results unchanged).
target_compile_options(tomato_cloth PRIVATE -fno-math-errno)
