# The simulator: world, vehicle, sensors, payload, camera and LiDAR.
# Links only the SDK (never controller code); OpenCV stays inside the two
# camera/marker sources.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs aruco)

file(GLOB AERONDT_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(aerondt_sim SHARED ${AERONDT_SIM_SOURCES})
add_library(aerondt::sim ALIAS aerondt_sim)
set_target_properties(aerondt_sim PROPERTIES EXPORT_NAME sim
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(aerondt_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(aerondt_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(aerondt_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(aerondt_sim
  PUBLIC aerondt::framework Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json ${OpenCV_LIBS})
# World/vehicle search: the source tree and the install tree.
target_compile_definitions(aerondt_sim PRIVATE
  AERONDT_SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  AERONDT_SIM_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/aerondt")
aerondt_warnings(aerondt_sim)

install(TARGETS aerondt_sim EXPORT aerondtTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aerondt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY worlds/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aerondt/worlds)
install(DIRECTORY vehicles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aerondt/vehicles)
