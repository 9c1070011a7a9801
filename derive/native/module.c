/* CPython entry point of the compiled-in library modules derive.native._ade_double and _ade_float
 * (setup.py): the same shared object holds the generated C library and its batch shim (batch.c),
 * which derive/native/compiled.py calls through ctypes. This file only makes the object an
 * importable module, found by the import system like any extension, that states what it was built
 * from. Built with -DADE_MODULE=<module name> -DADE_SOURCE_SHA256=<hex digest of generated/c>
 * (derive/native/digest.py), and -DADE_SINGLE_PRECISION for the float module. Stable ABI: one
 * build serves every CPython from 3.11 on. */
#define Py_LIMITED_API 0x030B0000
#include <Python.h>

#define ADE_STR_(x) #x
#define ADE_STR(x) ADE_STR_(x)
#define ADE_CAT_(a, b) a##b
#define ADE_CAT(a, b) ADE_CAT_(a, b)

#ifdef ADE_SINGLE_PRECISION
#define ADE_PRECISION_NAME "float"
#else
#define ADE_PRECISION_NAME "double"
#endif

static struct PyModuleDef ade_module = {
    PyModuleDef_HEAD_INIT, "derive.native." ADE_STR(ADE_MODULE),
    "The generated ADE arm C library, compiled at install time (" ADE_PRECISION_NAME "); "
    "called through derive.native.compiled.",
    -1, NULL, NULL, NULL, NULL, NULL};

PyMODINIT_FUNC ADE_CAT(PyInit_, ADE_MODULE)(void);
PyMODINIT_FUNC ADE_CAT(PyInit_, ADE_MODULE)(void) {
    PyObject *m = PyModule_Create(&ade_module);
    if (m == NULL) {
        return NULL;
    }
    if (PyModule_AddStringConstant(m, "SOURCE_SHA256", ADE_STR(ADE_SOURCE_SHA256)) < 0
        || PyModule_AddStringConstant(m, "PRECISION", ADE_PRECISION_NAME) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
