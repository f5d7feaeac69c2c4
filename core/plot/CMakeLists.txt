# Learning-curve plots (PNG) drawn with OpenCV.
apprentice_library(apprentice_plot SOURCES line_plot.cc DEPS apprentice_common ${OpenCV_LIBS})
target_include_directories(apprentice_plot SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
