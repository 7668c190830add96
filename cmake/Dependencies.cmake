# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)          # Debian 0.7.0: target is `yaml-cpp`
find_package(HDF5 REQUIRED COMPONENTS C) # Debian 1.10.8 serial, C API
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(TARGET yaml-cpp::yaml-cpp)
  set(REACTDEM_YAML yaml-cpp::yaml-cpp)
else()
  set(REACTDEM_YAML yaml-cpp)
endif()
find_package(NLopt REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of the scenario text in the provenance
