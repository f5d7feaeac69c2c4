# apprentice-demos: record (policy snapshots), script (Ceres IK insertion, Ceres shooting MPC,
# analytic classic-control controllers, a standing-balance LQR for humanoid), info and merge of
# demonstration datasets.
apprentice_library(apprentice_demo_tools
  SOURCES demonstrator.cc dataset_tools.cc shooting.cc classic.cc arm_ik.cc insertion_script.cc balance_lqr.cc sources.cc
  DEPS apprentice_demos apprentice_envs apprentice_policy Ceres::ceres Eigen3::Eigen)
apprentice_executable(apprentice-demos SOURCES main.cc DEPS apprentice_demo_tools apprentice_runtime CLI11::CLI11)
