#!/usr/bin/env python3
"""One summary of all JUnit XML results under a folder (gtest, pytest, rostest, rosunit).

Counts <testcase> elements, so gtest's nested <testsuites> and rostest's wrapper files do not count twice: a rostest
writes rostest-*.xml (the launch as a whole) and rosunit-*.xml (the test node's cases); only the cases are counted, and
a rostest file counts as one case of its own only when it reports a failure (e.g. a node that crashed or timed out).
Prints one line per skipped case (with its reason), one per failing case and a closing line 'N passed, N failed'. Exits 1 on any failure, on a MISSING-*.xml
(a runner that wrote no result), or when no test ran at all.
"""
import os
import sys
import xml.etree.ElementTree as ET


def cases(path):
    root = ET.parse(path).getroot()
    for tc in root.iter("testcase"):
        bad = [c for c in tc if c.tag in ("failure", "error")]
        skipped = [(c.get("message") or c.text or "skipped").strip() for c in tc if c.tag == "skipped"]
        yield tc.get("classname", ""), tc.get("name", ""), bad, skipped


def main(folder):
    passed, failed, skipped, failures, skips = 0, 0, 0, [], []
    if not os.path.isdir(folder):
        print("test summary: no results folder %s" % folder)
        return 1
    for dirpath, _, files in sorted(os.walk(folder)):
        for f in sorted(files):
            if not f.endswith(".xml"):
                continue
            path = os.path.join(dirpath, f)
            pkg = os.path.basename(dirpath)
            if f.startswith("MISSING-"):
                failed += 1
                failures.append("%s/%s: the runner wrote no result" % (pkg, f))
                continue
            try:
                results = list(cases(path))
            except ET.ParseError as e:
                failed += 1
                failures.append("%s/%s: unreadable result (%s)" % (pkg, f, e))
                continue
            wrapper = f.startswith("rostest-")
            for cls, name, bad, skip in results:
                if bad:
                    failed += 1
                    msg = (bad[0].get("message") or bad[0].text or "").strip().splitlines()
                    failures.append("%s/%s: %s.%s %s" % (pkg, f, cls, name, msg[0][:200] if msg else ""))
                elif wrapper:
                    continue  # the rosunit file of the same test holds its cases
                elif skip:
                    skipped += 1
                    skips.append("%s/%s: %s.%s: %s" % (pkg, f, cls, name, skip[0].splitlines()[0][:200]))
                else:
                    passed += 1
    for line in skips:
        print("SKIPPED " + line)  # why, so that a skip is never mistaken for a pass
    for line in failures:
        print("FAILED " + line)
    total = passed + failed
    print("rescue tests: %d passed, %d failed, %d skipped" % (passed, failed, skipped))
    if total == 0:
        print("test summary: no test ran")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "build/test_results"))
