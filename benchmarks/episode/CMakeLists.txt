# cb_episode: the one episode loop (episode.h) and the typed trial records with their one writer
# and reader (episode_record.h). No simulator: any Cell.
add_library(cb_episode episode.cpp episode_record.cpp)
target_include_directories(cb_episode PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_episode PUBLIC cb_cell cb_policies cb_perception cb_referee
                      nlohmann_json::nlohmann_json)
cb_warnings(cb_episode)

# cb_episode_pictures: pictures of single- and dual-arm decisions for strips and figures.
add_library(cb_episode_pictures pictures.cpp)
target_include_directories(cb_episode_pictures PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_episode_pictures PUBLIC cb_cell cb_policies cb_policy_dual_arm
                      opencv_imgproc)
cb_warnings(cb_episode_pictures)
