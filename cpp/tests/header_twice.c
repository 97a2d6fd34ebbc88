/*
 * include/vtile.h on its own: it must compile first in a translation unit
 * (self-contained), twice (guarded), and both as C and as C++ (this file is
 * also built as C++ by cpp/CMakeLists.txt), and link against the library.
 */
#include "vtile.h"
#include "vtile.h"

int main(void) {
    vt_options options = vt_options_default();
    vt_status status = VT_OK;
    vt_method method = VT_METHOD_VERTEX;
    vt_result *result = 0;
    vt_progress_fn progress = 0;
    vt_result_free(result);
    (void)progress;
    return (options.method == method && status == VT_OK && vt_version()[0] != '\0' &&
            vt_status_str(VT_ERR_PANIC)[0] != '\0')
               ? 0
               : 1;
}
