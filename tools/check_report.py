"""The verdict of a source check (check_layers.py, check_sizes.py): one JUnit test case, and a
line on stdout; shared so that every check reports the same way to tools/summarize_tests.py."""
import os
from xml.sax.saxutils import escape


def report(suite, case, problems, out, failure, ok_line):
    """Writes <out> (JUnit XML, one case; skipped when out is None), prints the verdict and
    returns the exit code: 1 with `problems` (each on its own line), else 0."""
    if out:
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        body = '<failure message="%s">%s</failure>' % (escape(failure), escape("\n".join(problems))) if problems else ""
        with open(out, "w") as f:
            f.write('<testsuite name="%s" tests="1" failures="%d"><testcase name="%s">%s</testcase></testsuite>\n'
                    % (suite, 1 if problems else 0, case, body))
    if problems:
        print("%s: FAILED, %s:" % (suite, failure))
        print("\n".join(problems))
        return 1
    print("%s: %s" % (suite, ok_line))
    return 0
