find_package(glm REQUIRED)
add_library(smash_frontend STATIC capture.cpp parse.cpp attribute.cpp shader.cpp shader_file.cpp texture.cpp)
add_library(smash::frontend ALIAS smash_frontend)
target_include_directories(smash_frontend PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Capture needs the IR alone: compiling a shader is the layer above (kernel/).
target_link_libraries(smash_frontend PUBLIC smash_ir glm::glm)
set_target_properties(smash_frontend PROPERTIES EXPORT_NAME frontend)
