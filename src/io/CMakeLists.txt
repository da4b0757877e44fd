# Writers: OBJ, PLY, PNG, RIB, report.json.
find_package(PNG REQUIRED)
tomato_module(tomato_io DEPS tomato_scene nlohmann_json::nlohmann_json PNG::PNG)
