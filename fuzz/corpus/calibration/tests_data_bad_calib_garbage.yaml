%YAML:1.0
---
{[}: ::: ]]
 not a calibration
