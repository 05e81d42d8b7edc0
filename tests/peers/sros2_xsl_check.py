"""Compares our policy -> permissions transform with SROS2's own XSL (a manual check, not in CI:
it needs lxml and a checkout of ros2/sros2).

    python sros2_xsl_check.py SROS2_CHECKOUT POLICY.xml ENCLAVE PERMISSIONS.xml

PERMISSIONS.xml is what `quartic_gait security create-permission` wrote for ENCLAVE from
POLICY.xml. SROS2's sros2/policy/templates/dds/permissions.xsl is applied to the same policy
(reduced to ENCLAVE, as sros2's get_policy does) with the validity and domain of ours and
allow_ros_discovery_topic=1 (what sros2 passes for rmw_fastrtps/cyclonedds/connextdds); both
documents are canonicalized (C14N, blank text removed) and compared. Prints IDENTICAL or the two.
"""
import sys
from pathlib import Path

from lxml import etree


def canon(root):
    c14n = etree.tostring(root, method="c14n")
    parser = etree.XMLParser(remove_blank_text=True)
    return etree.tostring(etree.fromstring(c14n, parser), pretty_print=True).decode()


def main():
    checkout, policy_path, enclave, ours_path = sys.argv[1:5]
    xsl_path = Path(checkout) / "sros2/sros2/policy/templates/dds/permissions.xsl"
    policy = etree.parse(policy_path)
    for e in policy.findall("enclaves/enclave"):
        if e.get("path") != enclave:
            e.getparent().remove(e)
    ours = etree.parse(ours_path)
    validity = ours.find("permissions/grant/validity")
    domain = ours.find("permissions/grant/allow_rule/domains/id").text
    xsl = etree.XSLT(etree.parse(str(xsl_path)))
    theirs = xsl(
        policy,
        not_valid_before=etree.XSLT.strparam(validity.find("not_before").text),
        not_valid_after=etree.XSLT.strparam(validity.find("not_after").text),
        allow_ros_discovery_topic=etree.XSLT.strparam("1"),
    )
    for el in theirs.findall("permissions/grant/*/domains/id"):
        el.text = domain
    a, b = canon(theirs.getroot()), canon(ours.getroot())
    if a == b:
        print("IDENTICAL")
        return 0
    print("SROS2:\n" + a + "\nours:\n" + b)
    return 1


if __name__ == "__main__":
    sys.exit(main())
