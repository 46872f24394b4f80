// Placeholder: filled by the cohesion test family.
#include <gtest/gtest.h>
