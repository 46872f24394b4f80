// Placeholder: filled by the piston test family.
#include <gtest/gtest.h>
