# The OpenGL viewer: GLFW window, OpenGL 3.3 core, Dear ImGui panels; EGL for offscreen frames.
# Debian's libimgui-dev is a static libimgui.a (built with -fPIC, all back ends inside, the GLFW
# and OpenGL3 ones included) described by pkg-config's imgui.pc, headers in /usr/include/imgui.
if(CHOREO_WITH_GLFW)
  find_package(glfw3 3.3 REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(PNG REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()

set(render_gl_core gl_scene.cc gl_scene.h gl_api.h meshes.cc meshes.h offscreen.cc offscreen.h
  orbit_camera.cc orbit_camera.h png_file.cc png_file.h)
choreo_add_plugin(render_gl
  SOURCES  plugin.cc viewer.cc viewer.h ${render_gl_core}
  DEPS     glfw OpenGL::GL OpenGL::EGL PkgConfig::IMGUI PNG::PNG
  REQUIRES CHOREO_WITH_GLFW
  TESTS    tests/meshes_test.cc tests/orbit_camera_test.cc tests/gl_scene_test.cc
           tests/viewer_test.cc viewer.cc ${render_gl_core})

if(TARGET choreo_render_gl)
  # imgui's symbols stay inside the module rather than joining the process's global namespace
  target_link_options(choreo_render_gl PRIVATE "LINKER:--exclude-libs,ALL")
endif()
