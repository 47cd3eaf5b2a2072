# expect: missing_include.yaml:2:10: cannot use '.*no_such_base.yaml': cannot read scenario file: no such file
extends: no_such_base.yaml
