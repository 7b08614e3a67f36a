/* Broken plugin: the default of 'gain' (5) lies outside its range [0, 2]. Caught by
 * descriptor.params. */
#define BROKEN_GAIN_DEFAULT 5.0
#include "base.h"
