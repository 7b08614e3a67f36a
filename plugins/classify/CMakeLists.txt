# saccade_classify: trainable classifiers (adaboost: discrete AdaBoost, decision stumps,
# one-vs-all; svm: libsvm C-SVC; pca: principal component projection; reject: threshold or
# perceptron rejection of a classifier's decisions).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY NAMES svm REQUIRED)
saccade_add_plugin(NAME saccade_classify
  SOURCES plugin.cpp adaboost.cpp adaboost_model.cpp svm.cpp svm_model_file.cpp pca.cpp
    reject.cpp reject_model.cpp
  LIBRARIES ${LIBSVM_LIBRARY} Eigen3::Eigen opencv_core)
target_include_directories(saccade_classify PRIVATE ${LIBSVM_INCLUDE_DIR})
set_property(GLOBAL APPEND PROPERTY SACCADE_FIRST_PARTY_PLUGINS saccade_classify)

if(BUILD_TESTING)
  add_executable(saccade_classify_tests ${CMAKE_SOURCE_DIR}/tests/doctest_main.cpp
    adaboost_model_test.cpp adaboost_test.cpp adaboost_teach_test.cpp haar_adaboost_test.cpp
    adaboost_model.cpp
    svm_test.cpp pca_test.cpp svm_model_file.cpp reject_model_test.cpp reject_test.cpp
    reject_model.cpp)
  target_link_libraries(saccade_classify_tests PRIVATE saccade_test_harness opencv_core
    opencv_imgproc)
  # haar_adaboost_test.cpp runs the classifier on saccade_features' Haar features.
  add_dependencies(saccade_classify_tests saccade_classify saccade_features)
  target_compile_definitions(saccade_classify_tests PRIVATE
    SACCADE_TEST_PLUGIN="$<TARGET_FILE:saccade_classify>"
    SACCADE_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_scratch"
    SACCADE_FEATURES_PLUGIN="$<TARGET_FILE:saccade_features>"
    SACCADE_CLASSIFY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME classify COMMAND saccade_classify_tests)
endif()
