# The controller as a command producer for `evoloco-log verify` (controller_log_producer.h): the
# controller side of the log tool, so logger/ does not reach into the controller.
add_library(controller_log_producer STATIC controller_log_producer.cpp)
target_link_libraries(controller_log_producer PUBLIC controller logger)
