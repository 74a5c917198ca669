# fabric::common — header-only vocabulary shared by every library (Result, Status).
add_library(fabric_common INTERFACE)
add_library(fabric::common ALIAS fabric_common)
target_include_directories(fabric_common INTERFACE include)
