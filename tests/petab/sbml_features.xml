<?xml version="1.0" encoding="UTF-8"?>
<!-- Every SBML feature attain reads, in one model: tests/petab/sbml_model_test.cpp checks its
     right-hand side against the same equations written by hand, and its Jacobians against
     central differences. -->
<sbml xmlns="http://www.sbml.org/sbml/level3/version1/core" level="3" version="1">
  <model id="features">
    <listOfFunctionDefinitions>
      <functionDefinition id="saturating">
        <math xmlns="http://www.w3.org/1998/Math/MathML">
          <lambda><bvar><ci> x </ci></bvar><bvar><ci> k </ci></bvar>
            <apply><divide/><ci> x </ci><apply><plus/><ci> k </ci><ci> x </ci></apply></apply>
          </lambda>
        </math>
      </functionDefinition>
    </listOfFunctionDefinitions>
    <listOfCompartments>
      <compartment id="default" size="2" constant="true" spatialDimensions="3"/>
      <compartment id="small" size="0.5" constant="true" spatialDimensions="3"/>
    </listOfCompartments>
    <listOfSpecies>
      <species id="A" compartment="default" initialConcentration="1.5" hasOnlySubstanceUnits="false" boundaryCondition="false" constant="false"/>
      <species id="B" compartment="small" initialAmount="0.25" hasOnlySubstanceUnits="true" boundaryCondition="false" constant="false"/>
      <species id="C" compartment="default" initialAmount="3" hasOnlySubstanceUnits="false" boundaryCondition="true" constant="false"/>
      <species id="D" compartment="default" initialConcentration="0" hasOnlySubstanceUnits="false" boundaryCondition="false" constant="false"/>
      <species id="total" compartment="default" initialConcentration="0" hasOnlySubstanceUnits="false" boundaryCondition="false" constant="false"/>
    </listOfSpecies>
    <listOfParameters>
      <parameter id="k1" value="0.7" constant="true"/>
      <parameter id="case" value="0.2" constant="true"/>
      <parameter id="k3" constant="true"/>
      <parameter id="clock" value="0" constant="false"/>
    </listOfParameters>
    <listOfInitialAssignments>
      <initialAssignment symbol="k3">
        <math xmlns="http://www.w3.org/1998/Math/MathML"><apply><times/><cn> 2 </cn><ci> k1 </ci></apply></math>
      </initialAssignment>
      <initialAssignment symbol="D">
        <math xmlns="http://www.w3.org/1998/Math/MathML"><apply><plus/><ci> A </ci><ci> k3 </ci></apply></math>
      </initialAssignment>
    </listOfInitialAssignments>
    <listOfRules>
      <assignmentRule variable="total">
        <math xmlns="http://www.w3.org/1998/Math/MathML"><apply><plus/><ci> A </ci><ci> D </ci></apply></math>
      </assignmentRule>
      <rateRule variable="clock">
        <math xmlns="http://www.w3.org/1998/Math/MathML"><cn> 1 </cn></math>
      </rateRule>
      <rateRule variable="D">
        <math xmlns="http://www.w3.org/1998/Math/MathML">
          <apply><plus/>
            <apply><times/><apply><minus/><ci> k3 </ci></apply><ci> D </ci></apply>
            <apply><log/><logbase><cn> 2 </cn></logbase><apply><plus/><cn> 1 </cn><ci> total </ci></apply></apply>
            <apply><root/><degree><cn> 3 </cn></degree><apply><plus/><cn> 1 </cn><ci> B </ci></apply></apply>
          </apply>
        </math>
      </rateRule>
    </listOfRules>
    <listOfReactions>
      <reaction id="r1" reversible="false" fast="false">
        <listOfReactants><speciesReference species="A" stoichiometry="2" constant="true"/></listOfReactants>
        <listOfProducts><speciesReference species="B" stoichiometry="1" constant="true"/></listOfProducts>
        <listOfModifiers><modifierSpeciesReference species="C"/></listOfModifiers>
        <kineticLaw>
          <math xmlns="http://www.w3.org/1998/Math/MathML">
            <apply><times/><ci> default </ci><ci> k1 </ci><ci> C </ci>
              <apply><ci> saturating </ci><ci> A </ci><ci> case </ci></apply></apply>
          </math>
        </kineticLaw>
      </reaction>
      <reaction id="r2" reversible="false" fast="false">
        <listOfReactants><speciesReference species="B" stoichiometry="1" constant="true"/></listOfReactants>
        <listOfProducts><speciesReference species="A" stoichiometry="1" constant="true"/></listOfProducts>
        <kineticLaw>
          <math xmlns="http://www.w3.org/1998/Math/MathML">
            <apply><times/><ci> k1 </ci><ci> B </ci>
              <piecewise>
                <piece><cn> 1 </cn><apply><lt/><csymbol encoding="text" definitionURL="http://www.sbml.org/sbml/symbols/time"> t </csymbol><cn> 5 </cn></apply></piece>
                <piece><cn> 3 </cn><apply><and/><apply><geq/><ci> A </ci><cn> 1 </cn></apply><apply><not/><apply><gt/><ci> B </ci><cn> 10 </cn></apply></apply></apply></piece>
                <otherwise><apply><exp/><apply><minus/><ci> A </ci></apply></apply></otherwise>
              </piecewise>
            </apply>
          </math>
          <listOfLocalParameters><localParameter id="k1" value="0.3"/></listOfLocalParameters>
        </kineticLaw>
      </reaction>
    </listOfReactions>
  </model>
</sbml>
