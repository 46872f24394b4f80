# The engine library. Files by stage of the time step (step.cpp is the step):
#   integrate        free velocities (stage 1) and positions (stage 6)
#   neighbour_search candidate pairs (stage 2)
#   integrate_3d, neighbour_search_3d  the same two stages in 3D (spheres, planes; issue 14)
#   contact_set      persistent contacts, frames, necks, Delassus blocks, warm start (3, 4, 7)
#   contact_law      the local projection of one contact
#   solver           stage 5: the contact problem; solver_kernel the one row update and stopping
#                    rule; solver_sweep the iteration; solver_sequential and solver_strips the
#                    orderings (one thread, parallel strips); solver_anderson the acceleration;
#                    solver_newton the Newton correction of the normal impulses;
#                    thread_team the threads of the strips
#   world            the library API
add_library(compacta_engine
  bodies.cpp
  contact_set.cpp
  contact_set_3d.cpp
  integrate.cpp
  integrate_3d.cpp
  neighbour_search.cpp
  neighbour_search_3d.cpp
  solver.cpp
  solver_anderson.cpp
  solver_newton.cpp
  solver_mprgp.cpp
  solver_sequential.cpp
  solver_strips.cpp
  solver_sweep.cpp
  thread_team.cpp
  state_io.cpp
  step.cpp
  world.cpp
  world_3d.cpp
)
target_include_directories(compacta_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Threads of the strip sweep (thread_team.cpp).
find_package(Threads REQUIRED)
target_link_libraries(compacta_engine PUBLIC Threads::Threads)
# Sparse LDLᵀ of the Newton correction (solver_newton.cpp): Eigen, header-only (libeigen3-dev).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(compacta_engine PRIVATE Eigen3::Eigen)
