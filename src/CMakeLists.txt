# The engine library. Files by stage of the time step (step.cpp is the step):
#   integrate        free velocities (stage 1) and positions (stage 6)
#   neighbour_search candidate pairs (stage 2)
#   contact_set      persistent contacts, frames, necks, Delassus blocks, warm start (3, 4, 7)
#   contact_law      the local projection of one contact
#   solver_nlgs      nonlinear Gauss–Seidel (stage 5)
#   solver_colored   graph-coloured Gauss–Seidel, parallel (stage 5); solver_team its threads
#   world            the library API
add_library(compacta_engine
  bodies.cpp
  contact_set.cpp
  integrate.cpp
  neighbour_search.cpp
  solver_colored.cpp
  solver_nlgs.cpp
  solver_team.cpp
  state_io.cpp
  step.cpp
  world.cpp
)
target_include_directories(compacta_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Threads of the coloured sweep (solver_team.cpp).
find_package(Threads REQUIRED)
target_link_libraries(compacta_engine PUBLIC Threads::Threads)
