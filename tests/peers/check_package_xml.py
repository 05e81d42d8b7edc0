"""package.xml as catkin_pkg reads it.

argv[1]: path of package.xml
stdout: {"format": 3, "name": ..., "version": ..., "buildtool_depends": [...], "build_depends": [...],
         "build_export_depends": [...], "exec_depends": [...], "test_depends": [...],
         "member_of_groups": [...], "build_type": ..., "licenses": [...], "maintainers": [...],
         "warnings": [...]}
"""

import json
import os
import sys

from catkin_pkg.package import parse_package


def names(deps):
    return sorted(d.name for d in deps if d.evaluated_condition is not False)


def main():
    warnings = []
    pkg = parse_package(sys.argv[1], warnings=warnings)
    pkg.evaluate_conditions(os.environ)
    pkg.validate(warnings=warnings)
    json.dump({
        'format': pkg.package_format,
        'name': pkg.name,
        'version': pkg.version,
        'buildtool_depends': names(pkg.buildtool_depends),
        'build_depends': names(pkg.build_depends),
        'build_export_depends': names(pkg.build_export_depends),
        'exec_depends': names(pkg.exec_depends),
        'test_depends': names(pkg.test_depends),
        'member_of_groups': sorted(g.name for g in pkg.member_of_groups),
        'build_type': pkg.get_build_type(),
        'licenses': [str(lic) for lic in pkg.licenses],
        'maintainers': [m.name for m in pkg.maintainers],
        'warnings': warnings,
    }, sys.stdout)
    sys.stdout.write('\n')


if __name__ == '__main__':
    main()
