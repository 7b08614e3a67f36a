/* Broken plugin: built for ABI major 2. Caught by library.abi_version. */
#define BROKEN_ABI_MAJOR 2
#include "base.h"
