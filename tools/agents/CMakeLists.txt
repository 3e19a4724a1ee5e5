# Agents tools: seal-rsu, seal-vehicle, seal-launch (issue 7).
foreach(tool rsu vehicle launch)
  add_executable(seal-${tool} seal_${tool}.cpp)
  target_link_libraries(seal-${tool} PRIVATE seal::agents CLI11::CLI11 nlohmann_json::nlohmann_json)
  seal_set_warnings(seal-${tool})
endforeach()
