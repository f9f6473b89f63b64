// The OpenGL 3.3 core API as the viewer calls it: prototypes from the Khronos core header,
// resolved at link time against libglvnd's libOpenGL, which dispatches to whichever context
// (GLX window or EGL offscreen) is current. No loader is needed on Linux.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
