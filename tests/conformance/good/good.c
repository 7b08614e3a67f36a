/* A known-good plugin for the conformance tests: the GRAY8 "invert" filter of ../broken/base.h
 * with no defect planted. It must pass every check, so that a check that fails everything is
 * caught. */
#define BROKEN_NODE_ID "org.saccade_tests.good"
#include "../broken/base.h"
