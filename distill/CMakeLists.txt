# distill/: the optional LibTorch network distilled from the solver's
# pseudo-labels (issue 9). Only the training state (no LibTorch) builds
# without -DFLS3D_WITH_TORCH=ON.

# The training state file (distill_state.h): plain C++, tested in every build.
add_library(fls3d_distill_state distill_state.cc)
target_include_directories(fls3d_distill_state PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_distill_state PRIVATE fls3d_io)
if(BUILD_TESTING)
  fls3d_add_test(NAME distill_state_test
    SOURCES distill_state_test.cc
    LIBS fls3d_distill_state)
endif()
if(NOT FLS3D_WITH_TORCH)
  return()
endif()

# The network, its training on `fls3d label` outputs and its inference.
add_library(fls3d_distill
  distill_trainer.cc
  eae_net.cc
  label_set.cc
  network_inference.cc
)
target_include_directories(fls3d_distill PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fls3d_distill
  PUBLIC fls3d_torch_warp fls3d_distill_state fls3d_io fls3d_solver
         ${TORCH_LIBRARIES}
  PRIVATE fls3d_label)

if(BUILD_TESTING)
  fls3d_add_test(NAME distill_test
    SOURCES
      distill_trainer_test.cc
      eae_net_test.cc
      cost_volume_test.cc
    LIBS fls3d_distill fls3d_label fls3d_io
    LABEL torch)
endif()

# The differentiable inverse warp (Algorithm 1 with grid_sample) and the
# paper's self-supervised loss (Eq. 15-17) in LibTorch.
add_library(fls3d_torch_warp
  self_supervised_loss.cc
  torch_warp.cc
  triplet_tensors.cc
)
target_include_directories(fls3d_torch_warp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fls3d_torch_warp PUBLIC fls3d_solver ${TORCH_LIBRARIES})

if(BUILD_TESTING)
  fls3d_add_test(NAME torch_warp_test
    SOURCES
      torch_warp_test.cc
      self_supervised_loss_test.cc
    LIBS fls3d_torch_warp fls3d_solver
    LABEL torch)
endif()
