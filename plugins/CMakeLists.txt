# One folder per loadable plugin (DESIGN.md §7). Plugins see sdk/ only.
add_subdirectory(integrators)
add_subdirectory(particles)
add_subdirectory(environments)
add_subdirectory(render_embree)
add_subdirectory(spring_mesh)
add_subdirectory(obstacles)
add_subdirectory(render_gl)
