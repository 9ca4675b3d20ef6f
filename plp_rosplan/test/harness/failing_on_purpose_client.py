#!/usr/bin/env python3
"""The test of failing_on_purpose.test: one assertion that fails."""

import sys
import unittest

import rostest


class FailingOnPurpose(unittest.TestCase):
    def test_fails(self) -> None:
        self.assertEqual(1, 2, "this test fails on purpose: the harness must count it failed")


if __name__ == "__main__":
    rostest.rosrun("plp_rosplan", "failing_on_purpose", FailingOnPurpose, sys.argv)
