rlrepro_module(tabular DEPS rlrepro_core nlohmann_json::nlohmann_json)
