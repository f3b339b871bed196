# gripsim-make-hand: generates models/barrett from gripsim::BarrettGeometry. The generator is a
# library too, so that test_hand_model can check the committed files against it.
add_library(gripsim_hand_description STATIC hand_description.cpp)
target_include_directories(gripsim_hand_description PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gripsim_hand_description PUBLIC gripsim_core PRIVATE gripsim_io)

find_package(CLI11 REQUIRED)
add_executable(make_hand main.cpp)
set_target_properties(make_hand PROPERTIES OUTPUT_NAME gripsim-make-hand
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(make_hand PRIVATE gripsim_hand_description CLI11::CLI11)
target_compile_definitions(make_hand PRIVATE GRIPSIM_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
