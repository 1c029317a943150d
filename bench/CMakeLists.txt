# The bench, in rooms by concern; docs/architecture.md says which room may use which. Each room is
# one library, linked only to the rooms below it, so the link graph follows the same direction.
find_package(Threads REQUIRED)

add_subdirectory(io)
add_subdirectory(metrics)
add_subdirectory(registry)
add_subdirectory(study)
add_subdirectory(experiments)
add_subdirectory(tuning)
add_subdirectory(identification)
add_subdirectory(timing)
add_subdirectory(cli)
