# The `sim` Platform: the simulator (aerondt::sim) behind the Platform interface.
if(NOT TARGET aerondt::sim)
  return()
endif()
aerondt_add_plugin(sim ENTRY sim_plugin.cpp LIBS aerondt::sim)
