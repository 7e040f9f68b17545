# smash_assets: glTF 2.0 and OBJ + MTL files read into world-space meshes, materials, textures,
# cameras and lights (Debian's tinygltf and tinyobjloader do the parsing).
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(tinyobjloader REQUIRED)
add_library(smash_assets STATIC asset.cpp gltf.cpp gltf_materials.cpp gltf_nodes.cpp gltf_skins.cpp gltf_animation.cpp obj.cpp)
add_library(smash::assets ALIAS smash_assets)
target_include_directories(smash_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smash_assets PUBLIC smash_ir glm::glm PRIVATE TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader)
