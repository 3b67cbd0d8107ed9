# The paper's contact controller (InteractionController "admittance") and the
# PD-only baseline ("pd_baseline").
aerondt_add_plugin(contact_controller ENTRY plugin.cpp
  SOURCES force_observer.cpp admittance_filter.cpp pd_controller.cpp controller_params.cpp
          contact_controller.cpp pivot_compensation.cpp gain_schedule.cpp
  LIBS fmt::fmt)
# Tests reach the module classes directly.
if(TARGET aerondt_contact_controller_static)
  target_include_directories(aerondt_contact_controller_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endif()
