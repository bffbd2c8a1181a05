# Device protocols, one target per driver, over irbnav_hal only (never the core, never Eigen, no OS).
add_subdirectory(gx3)
add_subdirectory(phone_mems)
add_subdirectory(fixlink)
