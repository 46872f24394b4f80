// Placeholder: filled by the determinism test family.
#include <gtest/gtest.h>
