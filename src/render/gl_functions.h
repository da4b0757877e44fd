#pragma once
// Every OpenGL function the renderer calls, as an X-macro list. The OSMesa backend
// points libepoxy's dispatch at OSMesa's own entry points for exactly these
// (libepoxy resolves GL through EGL or GLX, and an OSMesa context is neither), so a GL
// call added to src/render must be added here too, or it fails under --gl osmesa
// (tests/test_render_frames.cpp renders through both backends).
#define TOMATO_GL_FUNCTIONS(X)          \
    X(glActiveTexture)                  \
    X(glAttachShader)                   \
    X(glBindTexture)                    \
    X(glGenTextures)                    \
    X(glGenerateMipmap)                 \
    X(glTexImage2D)                     \
    X(glTexParameteri)                  \
    X(glBindBuffer)                     \
    X(glBindFramebuffer)                \
    X(glBindRenderbuffer)               \
    X(glBindVertexArray)                \
    X(glBlendFuncSeparate)              \
    X(glBlitFramebuffer)                \
    X(glBufferData)                     \
    X(glBufferSubData)                  \
    X(glCheckFramebufferStatus)         \
    X(glClear)                          \
    X(glClearColor)                     \
    X(glClearDepth)                     \
    X(glCompileShader)                  \
    X(glCreateProgram)                  \
    X(glCreateShader)                   \
    X(glDeleteFramebuffers)             \
    X(glDepthMask)                      \
    X(glDeleteRenderbuffers)            \
    X(glDeleteShader)                   \
    X(glDisable)                        \
    X(glDisableVertexAttribArray)       \
    X(glDrawArrays)                     \
    X(glEnable)                         \
    X(glEnableVertexAttribArray)        \
    X(glFramebufferRenderbuffer)        \
    X(glGenBuffers)                     \
    X(glGenFramebuffers)                \
    X(glGenRenderbuffers)               \
    X(glGenVertexArrays)                \
    X(glGetError)                       \
    X(glGetIntegerv)                    \
    X(glGetProgramInfoLog)              \
    X(glGetProgramiv)                   \
    X(glGetShaderInfoLog)               \
    X(glGetShaderiv)                    \
    X(glGetString)                      \
    X(glGetUniformLocation)             \
    X(glLinkProgram)                    \
    X(glPixelStorei)                    \
    X(glPolygonMode)                    \
    X(glReadPixels)                     \
    X(glRenderbufferStorage)            \
    X(glRenderbufferStorageMultisample) \
    X(glShaderSource)                   \
    X(glUniform1f)                      \
    X(glUniform1i)                      \
    X(glUniform2f)                      \
    X(glUniform3fv)                     \
    X(glUniformMatrix4fv)               \
    X(glUseProgram)                     \
    X(glVertexAttribPointer)            \
    X(glViewport)
