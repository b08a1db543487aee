# util/: small helpers every layer may use, depending on nothing of ours:
# the Check() error plumbing, statistics (the median), one thread pool for
# every parallel loop, timers and progress lines, a stable hash (fnv1a.h).
add_library(fls3d_util
  progress.cc
  statistics.cc
  thread_pool.cc
)
target_include_directories(fls3d_util PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_util PUBLIC Threads::Threads)

if(BUILD_TESTING)
  fls3d_add_test(NAME util_test
    SOURCES
      fnv1a_test.cc
      progress_test.cc
      statistics_test.cc
      thread_pool_test.cc
    LIBS fls3d_util)
endif()
