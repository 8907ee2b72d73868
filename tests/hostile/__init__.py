"""One test per defect of the hostile trial (issue 24): each fails on the code before its fix."""
