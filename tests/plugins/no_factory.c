/* Test library that offers no node factory: the host must refuse it. */
#define TEST_NODE_ID "test.no_factory.node"
#define TEST_NO_FACTORY
#include "minimal.h"
