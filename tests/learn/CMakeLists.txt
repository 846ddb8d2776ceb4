mop_add_test(learn
  SOURCES metrics_test.cpp cross_validation_test.cpp svm_test.cpp mlp_test.cpp knn_test.cpp
  DEPENDS mop::learn)
target_include_directories(test_learn SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${LIBSVM_INCLUDE_DIR})
