# Campaigns: campaign files (yaml-cpp), the trial plan, the threaded runner and the SQLite
# store with its reader.
add_library(gripsim_campaign
  src/campaign_file.cpp
  src/campaign_plan.cpp
  src/campaign_runner.cpp
  src/campaign_store.cpp
  src/fidelity.cpp
  src/select.cpp
)
target_include_directories(gripsim_campaign PUBLIC include)
target_link_libraries(gripsim_campaign PUBLIC gripsim_physics gripsim_io gripsim_core Threads::Threads
  PRIVATE gripsim_quality yaml-cpp SQLite::SQLite3)  # quality: Ferrari-Canny epsilon of each trial's grip
