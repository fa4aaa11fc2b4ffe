# The scene format: neutral description and strict loader, shared by marcher/ and reference/.
add_library(marchlab_scenes STATIC loader.cpp json_reader.cpp strict_json.cpp surface_reader.cpp
            expression.cpp expression_parser.cpp)
target_include_directories(marchlab_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(marchlab_scenes PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json)
