redmill_add_module(NAME planner DIRECTORY robot/planner
  PUBLIC_DEPS redmill::robot redmill::idw redmill::stability
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
