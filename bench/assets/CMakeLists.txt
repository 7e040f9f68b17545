# The scale asset and its benchmark: asset_generate writes a 1M-triangle glTF binary (a grid of
# icospheres with metallic-roughness materials, a camera and lights), asset_load prints how long
# a file takes to load and to reach its first pixel.
add_executable(asset_generate generate.cpp)
add_executable(asset_load asset_load.cpp)
target_link_libraries(asset_load PRIVATE smash_scenes smash_assets)
