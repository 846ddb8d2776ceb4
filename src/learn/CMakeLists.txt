# libsvm: linked statically and as a whole archive. PCL's libpcl_ml.so exports its own, older
# copy of libsvm (svm_train, svm_predict_values, ... with a different svm_model layout); with the
# shared libsvm, whichever library the dynamic linker meets first wins and mop would silently
# call PCL's copy with our structs (observed: garbage sv_indices, crash). Symbols defined in the
# executable itself always win, so the archive's members are pulled into every binary that
# links mop::learn.
# (mop_libsvm and LIBSVM_INCLUDE_DIR: cmake/MopDependencies.cmake)
mop_add_module(learn
  SOURCES archive.cpp types.cpp scaling.cpp cross_validation.cpp svm.cpp mlp.cpp knn.cpp
          metrics.cpp
  PUBLIC_DEPENDS mop::core opencv_core
  PRIVATE_DEPENDS "$<$<NOT:$<BOOL:$<TARGET_PROPERTY:MOP_LIBSVM_SHARED>>>:$<LINK_LIBRARY:WHOLE_ARCHIVE,mop_libsvm>>"
                  opencv_ml OpenMP::OpenMP_CXX)
# Shared objects (the Python module) cannot take the non-PIC libsvm.a: a target with the
# property MOP_LIBSVM_SHARED links Debian's libsvm.so instead and must list it before PCL among
# its DT_NEEDED entries (python/CMakeLists.txt), so that its copy is found before libpcl_ml's.
find_library(LIBSVM_SHARED_LIBRARY NAMES libsvm.so.3 libsvm.so)
target_include_directories(mop_learn SYSTEM PRIVATE ${LIBSVM_INCLUDE_DIR})
