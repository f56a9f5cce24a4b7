add_executable(flexdyn main.cpp)
target_link_libraries(flexdyn PRIVATE flexdyn_app_lib flexdyn_warnings)
file(GLOB FLEXDYN_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FLEXDYN_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(flexdyn_app_lib STATIC ${FLEXDYN_APP_SOURCES})
# src/app's own headers serve the tests in the build tree; they are not installed.
target_include_directories(flexdyn_app_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(flexdyn_app_lib PUBLIC flexdyn_io flexdyn_solvers PRIVATE
                      $<BUILD_INTERFACE:CLI11::CLI11> fmt::fmt $<BUILD_INTERFACE:flexdyn_warnings>)
target_compile_definitions(flexdyn_app_lib PRIVATE FLEXDYN_VERSION="${PROJECT_VERSION}")

# The whole library as one target, flexdyn::flexdyn, in the build tree and installed
# (docs/cpp.md); its headers are C++20.
add_library(flexdyn_library INTERFACE)
target_link_libraries(flexdyn_library INTERFACE flexdyn_app_lib)
target_compile_features(flexdyn_library INTERFACE cxx_std_20)
set_target_properties(flexdyn_library PROPERTIES EXPORT_NAME flexdyn)
add_library(flexdyn::flexdyn ALIAS flexdyn_library)
